fit edmund-nt32-921 --degree 7
