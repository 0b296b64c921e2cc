# populated by the factors module
