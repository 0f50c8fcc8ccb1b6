fit fisheye-aspherical --degree 7
