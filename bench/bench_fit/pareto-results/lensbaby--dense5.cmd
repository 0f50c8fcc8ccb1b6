fit lensbaby --degree 5
