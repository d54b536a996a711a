# Replaced by mk/sil.mk when the SIL runner lands (issue 5). Until then `make sil` says so
# and fails instead of pretending.
ifeq ($(wildcard mk/sil.mk),)
_sil: $(UNIT_BINS)
	@echo "make sil: the SIL runner (plant + firmware over LCM) is not built yet;" >&2
	@echo "          ran nothing. Use 'make test' for what exists." >&2
	@exit 1
endif
