fit kreitzer-tele --degree 7 --fit-flops 1211 --fit-degree 11
