fit fisheye-aspherical --degree 5
