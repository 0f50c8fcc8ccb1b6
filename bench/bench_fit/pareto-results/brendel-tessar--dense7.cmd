fit brendel-tessar --degree 7
