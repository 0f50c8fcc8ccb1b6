fit kreitzer-tele --degree 7
