fit brendel-tessar --degree 5
