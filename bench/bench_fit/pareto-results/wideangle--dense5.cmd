fit wideangle --degree 5
