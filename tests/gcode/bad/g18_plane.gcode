; expect: 3:1: G18 selects the XZ plane for arcs: this machine only supports G17 (XY) arcs
G1 X1
G18
