# a config whose settings were all commented out
# model: morita2002
