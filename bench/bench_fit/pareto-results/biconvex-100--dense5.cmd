fit biconvex-100 --degree 5
