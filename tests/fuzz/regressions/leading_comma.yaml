,name: missin-g_required
controller: [ivs]
