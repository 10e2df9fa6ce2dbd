# filled by Rendering tests
