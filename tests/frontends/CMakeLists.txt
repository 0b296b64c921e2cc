# tests of the frontends module
