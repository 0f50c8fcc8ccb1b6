fit edmund-nt32-921 --degree 7 --fit-plane stop --field-map auto --print-after=setup
