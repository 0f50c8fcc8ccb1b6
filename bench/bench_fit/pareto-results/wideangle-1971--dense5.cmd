fit wideangle-1971 --degree 5
