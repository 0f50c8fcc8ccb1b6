fit fisheye-iii --degree 5
