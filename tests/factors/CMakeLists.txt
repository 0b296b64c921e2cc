# tests of the factors module
