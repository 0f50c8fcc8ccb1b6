fit double-gauss --degree 7 --fit-plane stop --field-map cosines --fit-flops 1211 --fit-degree 11
