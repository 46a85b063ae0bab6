/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "liggghtsBridge.H"

#include "lammps.h"
#include "library.h"
#include "library_cfd_coupling.h"
#include "atom.h"
#include "update.h"
#include "modify.h"

#include <cstdlib>
#include <cstring>
#include <vector>

namespace stirtank
{

LiggghtsBridge::LiggghtsBridge
(
    MPI_Comm comm,
    const std::string& script,
    const std::string& logFile
)
:
    lmp_(nullptr),
    setupNext_(true)
{
    // "-screen none" crashes insert/pack on rank 0: send the screen to a file
    std::vector<std::string> args =
        {"liggghts", "-log", logFile, "-screen", logFile + ".screen"};
    std::vector<char*> argv;
    for (std::string& a : args)
    {
        argv.push_back(&a[0]);
    }
    lammps_open(int(argv.size()), argv.data(), comm, &lmp_);
    lammps_file(lmp_, script.c_str());
}


LiggghtsBridge::~LiggghtsBridge()
{
    if (lmp_)
    {
        lammps_close(lmp_);
        lmp_ = nullptr;
    }
}


void LiggghtsBridge::command(const std::string& cmd)
{
    lammps_command(lmp_, cmd.c_str());
}


void LiggghtsBridge::run(int nSteps)
{
    std::string cmd = "run " + std::to_string(nSteps);
    if (!setupNext_)
    {
        cmd += " pre no post no";
    }
    setupNext_ = false;
    lammps_command(lmp_, cmd.c_str());
}


bool LiggghtsBridge::hasFix(const std::string& id) const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->modify->find_fix(id.c_str()) >= 0;
}


void LiggghtsBridge::unfix(const std::string& id)
{
    command("unfix " + id);
    setupNext_ = true;
}


int LiggghtsBridge::maxTag() const
{
    return liggghts_get_maxtag(lmp_);
}


double LiggghtsBridge::timestep() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->update->dt;
}


double LiggghtsBridge::nParticles() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->natoms;
}


void LiggghtsBridge::allocate(double**& data, int width, double init) const
{
    allocate_external_double(data, width, "nparticles", init, lmp_);
}


void LiggghtsBridge::release(double**& data)
{
    // allocate_external_double makes one block plus a row-pointer array
    if (data)
    {
        std::free(data[0]);
        std::free(data);
        data = nullptr;
    }
}


void LiggghtsBridge::pull(const char* name, const char* type, double**& data) const
{
    data_liggghts_to_of(name, type, lmp_, reinterpret_cast<void*&>(data), "double");
}


void LiggghtsBridge::push(const char* name, const char* type, double** data) const
{
    data_of_to_liggghts(name, type, lmp_, static_cast<void*>(data), "double");
}

} // namespace stirtank
