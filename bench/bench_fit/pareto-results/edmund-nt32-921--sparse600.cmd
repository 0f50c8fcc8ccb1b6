fit edmund-nt32-921 --degree 7 --fit-flops 600 --fit-degree 11
