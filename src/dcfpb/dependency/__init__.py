"""Chapter 2.5 and Appendices A-B of the thesis: the pipeline stage ``dependency`` (workflow/rules/dependency.smk).

* ``study``       section 2.5: what ignoring a friction dependency does to the 1D response (Figs 2-36..2-39),
                  the thesis record list (Table 2-4) resolved against the catalogues;
* ``appendix_a``  Appendix A: record duration vs contact temperature (Table A-1, Fig A-1);
* ``appendix_b``  Appendix B: 1D vs 2D contact temperature (Table B-1);
* ``stage``       each rule's work: config in, Datasets / tables / figures out.
"""
