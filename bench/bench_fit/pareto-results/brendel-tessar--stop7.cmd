fit brendel-tessar --degree 7 --fit-plane stop --field-map auto --print-after=setup
