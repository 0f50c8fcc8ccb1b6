fit double-gauss-1930 --degree 5
