# web: see DESIGN.md
