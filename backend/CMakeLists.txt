# populated by the backend module
