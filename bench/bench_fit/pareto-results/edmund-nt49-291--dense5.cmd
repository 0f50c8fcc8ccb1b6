fit edmund-nt49-291 --degree 5
