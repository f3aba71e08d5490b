%YAML:1.0
---%YAML:1.0
--
-
fx: 504fx: 5.0