fit double-gauss-angenieux --degree 7 --fit-plane stop --field-map equidistant --fit-flops 1211 --fit-degree 11
