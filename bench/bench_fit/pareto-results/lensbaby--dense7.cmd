fit lensbaby --degree 7
