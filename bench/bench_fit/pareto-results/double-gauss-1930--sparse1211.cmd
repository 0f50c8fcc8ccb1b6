fit double-gauss-1930 --degree 7 --fit-flops 1211 --fit-degree 11
