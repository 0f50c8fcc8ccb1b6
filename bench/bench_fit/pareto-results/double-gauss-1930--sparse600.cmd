fit double-gauss-1930 --degree 7 --fit-flops 600 --fit-degree 11
