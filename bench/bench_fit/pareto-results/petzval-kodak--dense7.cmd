fit petzval-kodak --degree 7
