# tests of the backend module
