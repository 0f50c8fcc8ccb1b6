fit petzval-kodak --degree 5
