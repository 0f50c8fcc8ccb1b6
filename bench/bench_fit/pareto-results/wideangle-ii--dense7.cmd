fit wideangle-ii --degree 7
