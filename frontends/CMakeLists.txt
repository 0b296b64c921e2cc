# populated by the frontends module
