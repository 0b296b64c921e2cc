# populated by the bench module
