fit petzval --degree 5
