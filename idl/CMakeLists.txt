# placeholder, filled by the skeleton
