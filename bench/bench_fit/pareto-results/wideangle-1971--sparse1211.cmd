fit wideangle-1971 --degree 7 --fit-flops 1211 --fit-degree 11
