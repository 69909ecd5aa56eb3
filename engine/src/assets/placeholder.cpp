// placeholder until the assets module lands
