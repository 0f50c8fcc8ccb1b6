fit edmund-nt49-291 --degree 7 --fit-plane stop --field-map equidistant --fit-flops 1211 --fit-degree 11
