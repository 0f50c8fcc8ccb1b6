fit edmund-nt49-291 --degree 7 --fit-flops 600 --fit-degree 11
