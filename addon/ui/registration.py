"""Registration of a package's modules, in order (and unregistration in reverse)."""


def modules_registrar(*modules):
    """(register, unregister) calling each module's own, in the given order and back."""

    def register():
        for module in modules:
            module.register()

    def unregister():
        for module in reversed(modules):
            module.unregister()

    return register, unregister
