fit fisheye --degree 7
