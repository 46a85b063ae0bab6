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
#include "fix.h"
#include "force.h"

#include <cstdlib>
#include <cstring>
#include <sstream>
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


void LiggghtsBridge::define(const std::string& cmd)
{
    command(cmd);
    setUpNextRun();
}


long LiggghtsBridge::step() const
{
    return long(static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->update->ntimestep);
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


void LiggghtsBridge::pushFluidForce(double** drag, double** Ksl, double** uf) const
{
    auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
    LAMMPS_NS::Modify& modify = *lmp->modify;
    LAMMPS_NS::Atom& atom = *lmp->atom;
    const bool implicit = Ksl && uf;
    LAMMPS_NS::Fix* fDrag = modify.fix[modify.find_fix("dragforce")];
    LAMMPS_NS::Fix* fK = implicit ? modify.fix[modify.find_fix("Ksl")] : nullptr;
    LAMMPS_NS::Fix* fU = implicit ? modify.fix[modify.find_fix("uf")] : nullptr;
    // what couple/cfd/force adds to f in post_force at particle velocity v:
    // the explicit dragforce, plus Ksl (uf - v) for the implicit variant
    const auto fluidForce = [&](int i, int d, double v)
    {
        double f = fDrag->array_atom[i][d];
        if (implicit)
        {
            f += fK->vector_atom[i]*(fU->array_atom[i][d] - v);
        }
        return f;
    };
    const int n = atom.nlocal;
    // the last post_force saw the half-step velocity, v - dt/2 f/m now
    std::vector<double> old(3*n, 0.0);
    const double halfDt = 0.5*lmp->update->dt*lmp->force->ftm2v;
    for (int i = 0; i < n; ++i)
    {
        for (int d = 0; d < 3; ++d)
        {
            old[3*i + d] =
                fluidForce(i, d, atom.v[i][d] - halfDt*atom.f[i][d]/atom.rmass[i]);
        }
    }
    push("dragforce", "vector-atom", drag);
    if (implicit)
    {
        push("Ksl", "scalar-atom", Ksl);
        push("uf", "vector-atom", uf);
    }
    // ... and a set-up would add the new force at the full-step velocity
    for (int i = 0; i < n; ++i)
    {
        for (int d = 0; d < 3; ++d)
        {
            atom.f[i][d] += fluidForce(i, d, atom.v[i][d]) - old[3*i + d];
        }
    }
}

} // namespace stirtank
