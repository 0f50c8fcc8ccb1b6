fit double-gauss --degree 5
