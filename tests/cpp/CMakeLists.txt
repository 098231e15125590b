# placeholder until the C++ tests land
