# Host unit tests (added with the next commit).
