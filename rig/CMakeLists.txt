# rig: see DESIGN.md
