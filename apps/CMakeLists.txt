# populated by the apps module
