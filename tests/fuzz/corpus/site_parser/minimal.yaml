format: boomgov-site/1
name: x
