fit double-gauss-angenieux --degree 7 --fit-flops 2422 --fit-degree 11
