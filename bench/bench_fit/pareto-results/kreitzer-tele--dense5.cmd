fit kreitzer-tele --degree 5
