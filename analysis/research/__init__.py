"""Research: the causal and hold bounds, the do-no-harm rule's limit, the target designs.

The controllers' comparison and the reproduction's report use the causal bound and the
target prediction; everything else here runs only when research is asked for
(``wbr research``, ``wbr reproduce --research``).
"""
