{fx: 262.5, fy: 262.5, cx: 159.75, cy: 119.75, width: 320, height: 240}
