fit edmund-nt49-291 --degree 7 --fit-plane stop --field-map auto --print-after=setup
