fit wideangle --degree 7
