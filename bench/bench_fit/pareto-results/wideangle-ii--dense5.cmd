fit wideangle-ii --degree 5
