# generated from protocol/nodes/<kind>.toml by protocol/generate.py — do not edit
# the node kinds: nodes/apps/<kind>/ and protocol/nodes/<kind>.toml each
set(ORAC_KINDS boat hr oarangle oarlock seat stretcher)
