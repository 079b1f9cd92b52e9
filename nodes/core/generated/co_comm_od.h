/* generated from the communication objects (protocol/model.py, the same in every protocol/nodes/ file) by protocol/generate.py — do not edit */
#ifndef ORAC_CO_COMM_OD_H
#define ORAC_CO_COMM_OD_H

/* Entries of the communication area's table (co_od.h: co_comm_entries). */
#define CO_COMM_ENTRY_COUNT 167u

#endif /* ORAC_CO_COMM_OD_H */
