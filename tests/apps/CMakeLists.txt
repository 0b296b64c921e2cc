# tests of the apps module
