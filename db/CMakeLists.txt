# db: see DESIGN.md
