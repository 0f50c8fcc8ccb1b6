fit fisheye --degree 5
