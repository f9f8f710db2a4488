"""Desktop glue: the plugin object QGIS loads (menus, provider registration)."""
