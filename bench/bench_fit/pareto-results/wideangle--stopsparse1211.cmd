fit wideangle --degree 7 --fit-plane stop --field-map stereographic --fit-flops 1211 --fit-degree 11
