fit edmund-nt32-921 --degree 7 --fit-plane stop --field-map equisolid --fit-flops 1211 --fit-degree 11
