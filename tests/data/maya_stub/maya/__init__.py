# A stand-in for Maya's Python package in rigmap's tests: only maya.cmds (cmds.py).
