fit fisheye-iii --degree 7
