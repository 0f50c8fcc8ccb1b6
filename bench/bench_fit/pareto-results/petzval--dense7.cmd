fit petzval --degree 7
